#include "driver/output_settings.hpp"

namespace mlsale {

const SettingsTable<OutputSettings>& output_settings_table() {
  using O = OutputSettings;
  static const SettingsTable<O> table =
      SettingsTable<O>("output")
          .real("interval", &O::interval, "time between snapshots (0: first and last only)", 0.0,
                1e12)
          .real("progress_seconds", &O::progress_seconds,
                "seconds between progress lines on stderr (0: never)", 0.0, 1e6);
  return table;
}

const SettingsTable<SteadySettings>& steady_settings_table() {
  using S = SteadySettings;
  static const SettingsTable<S> table =
      SettingsTable<S>("steady")
          .real("tolerance", &S::tolerance,
                "stop when ||u(t) - u(t - steady.interval)|| / (steady.interval ||u(t)||) falls "
                "below this (0: run to t_end, which is otherwise the time limit)",
                0.0, 1.0)
          .real("interval", &S::interval, "time between steady-state checks", 1e-9, 1e6);
  return table;
}

OutputSettings output_settings(const Params& p) {
  OutputSettings s;
  output_settings_table().read_all(p, s);
  return s;
}

SteadySettings steady_settings(const Params& p) {
  SteadySettings s;
  if (p.is_declared("steady.tolerance")) steady_settings_table().read_all(p, s);
  return s;
}

}  // namespace mlsale
