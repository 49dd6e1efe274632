# The algorithm stages (namespace fitconnect::detail). core depends on nothing else of ours.
target_sources(fitconnect PRIVATE
  types.cpp
  huge_pages.cpp
  work_set.cpp
  spatial_order.cpp
  neighbors.cpp
  circle_fit.cpp
  fit_state.cpp
  schedule.cpp
  connect.cpp
  pass_fits.cpp
  tile_phase.cpp
  features.cpp
  curves.cpp
  hnn_crust.cpp
  blend.cpp
  reconstruct.cpp
)
