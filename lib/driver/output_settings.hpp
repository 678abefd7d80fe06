#pragma once
// The output.* keys of every time-dependent driver and the steady.* keys of the steady-state
// ones (cavity, cylinder), each declared once as a SettingsTable (params/settings_table.hpp):
// the structs' defaults are the declared ones.
#include "core/types.hpp"
#include "params/params.hpp"
#include "params/settings_table.hpp"

namespace mlsale {

struct OutputSettings {
  Real interval = 0;          // time between snapshots (0: first and last only)
  Real progress_seconds = 5;  // wall seconds between progress lines on stderr (0: never)
};

// Steady-state stop (observers/steady_state.hpp); tolerance 0: not a steady run.
struct SteadySettings {
  Real tolerance = 0;
  Real interval = 0.5;
};

const SettingsTable<OutputSettings>& output_settings_table();
const SettingsTable<SteadySettings>& steady_settings_table();

OutputSettings output_settings(const Params& p);
// SteadySettings{} (no steady stop) where the driver declares no steady.* keys.
SteadySettings steady_settings(const Params& p);

}  // namespace mlsale
