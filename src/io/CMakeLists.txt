# Point-file readers and result writers (depends on core's public types only).
target_sources(fitconnect PRIVATE
  read_points.cpp
  result_json.cpp
  write_result.cpp
)
