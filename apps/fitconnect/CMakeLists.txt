find_package(CLI11 REQUIRED)
add_executable(fitconnect_cli
  main.cpp
  cmd_reconstruct.cpp
  cmd_sample.cpp
  cmd_eval.cpp
)
set_target_properties(fitconnect_cli PROPERTIES OUTPUT_NAME fitconnect
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(fitconnect_cli PRIVATE fitconnect CLI11::CLI11 fitconnect_warnings)
# Pictures (`render`, `reconstruct --render`) when the cairo renderer is built.
if(TARGET fitconnect_render)
  target_sources(fitconnect_cli PRIVATE cmd_render.cpp)
  target_link_libraries(fitconnect_cli PRIVATE fitconnect_render nlohmann_json::nlohmann_json)
  target_compile_definitions(fitconnect_cli PRIVATE FITCONNECT_CLI_RENDER=1)
endif()
install(TARGETS fitconnect_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
