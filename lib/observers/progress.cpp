#include "observers/progress.hpp"

#include <cstdio>

namespace mlsale {

template <int Dim>
void Progress<Dim>::start(const RunView<Dim>& v) {
  chunk_ = progress_chunk(v.t_end, fixed_dt_);
  last_t_ = v.t;
  wall_.reset();
  last_line_ = 0;
}

template <int Dim>
void Progress<Dim>::observe(const RunView<Dim>& v) {
  last_t_ = v.t;
  if (!(seconds_ > 0) || wall_.seconds() - last_line_ <= seconds_) return;
  last_line_ = wall_.seconds();
  const auto st = v.stats();
  std::fprintf(stderr, "%s: t = %.6g / %.6g (%3.0f%%), steps %ld, dt %.3e, wall %.1f s",
               driver_.c_str(), v.t, v.t_end, 100 * v.t / v.t_end, st.steps, st.last_dt,
               wall_.seconds());
  if (steady_ && steady_->checked())
    std::fprintf(stderr, ", steady residual %.3e (stop below %.3e)", steady_->last_residual(),
                 steady_->tolerance());
  std::fprintf(stderr, "\n");
}

template class Progress<2>;

}  // namespace mlsale
