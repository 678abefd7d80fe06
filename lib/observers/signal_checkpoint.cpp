#include "observers/signal_checkpoint.hpp"

#include "observers/checkpoint.hpp"

namespace mlsale {

template <int Dim>
void SignalCheckpoint<Dim>::observe(const RunView<Dim>& v) {
  if (interrupt_signal() == 0 || v.t >= v.t_end) return;  // at t_end the run just finishes
  SnapshotWriter* w = snapshots_.writer();
  const std::size_t k = !w                                ? 0
                        : snapshots_.wrote_at_last_stop() ? w->count() - 1
                                                          : snapshots_.write_now(v);
  throw Interrupted(
      interrupt_message(driver_, interrupt_signal(), v.t, v.steps(), w ? w->path() : "", k));
}

template class SignalCheckpoint<2>;
template class SignalCheckpoint<3>;

}  // namespace mlsale
