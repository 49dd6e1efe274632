find_package(CLI11 REQUIRED)
add_executable(fitconnect_cli
  main.cpp
  report.cpp
  cmd_reconstruct.cpp
  cmd_sample.cpp
  cmd_eval.cpp
)
set_target_properties(fitconnect_cli PROPERTIES OUTPUT_NAME fitconnect
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(fitconnect_cli PRIVATE fitconnect CLI11::CLI11 fitconnect_warnings)
install(TARGETS fitconnect_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The program carries its own copy of the C++ runtime: loading and relocating libstdc++.so took
# about 0.8 ms of every run, a fifth of a small input's whole process (docs/performance.md,
# thirty-fourth round). The renderer plugin keeps the shared runtime, so nothing throws across
# the two (render_plugin.h). The sanitizer presets and the fuzzing build turn it off: their
# runtimes expect the shared one.
option(FITCONNECT_STATIC_CXX_RUNTIME "Link the fitconnect program with -static-libstdc++ -static-libgcc" ON)
if(FITCONNECT_STATIC_CXX_RUNTIME AND NOT FITCONNECT_BUILD_FUZZ)
  include(CheckLinkerFlag)
  check_linker_flag(CXX "-static-libstdc++;-static-libgcc" FITCONNECT_HAS_STATIC_CXX_RUNTIME)
  if(FITCONNECT_HAS_STATIC_CXX_RUNTIME)
    target_link_options(fitconnect_cli PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endif()
# Pictures (`render`, `reconstruct --render`) when the cairo renderer is built. The program links
# only the renderer's options; the drawing is a plugin it loads when it draws (renderer.h), so that
# runs without a picture do not load cairo and its libraries.
if(TARGET fitconnect_render)
  file(RELATIVE_PATH _fitconnect_plugin_dir "${CMAKE_INSTALL_FULL_BINDIR}"
       "${CMAKE_INSTALL_FULL_LIBDIR}/fitconnect")
  target_sources(fitconnect_cli PRIVATE cmd_render.cpp renderer.cpp)
  target_link_libraries(fitconnect_cli PRIVATE fitconnect_render_options nlohmann_json::nlohmann_json
                        ${CMAKE_DL_LIBS})
  target_compile_definitions(fitconnect_cli PRIVATE FITCONNECT_CLI_RENDER=1
                             "FITCONNECT_PLUGIN_DIR=\"${_fitconnect_plugin_dir}\"")

  add_library(fitconnect_render_plugin MODULE render_plugin.cpp)
  set_target_properties(fitconnect_render_plugin PROPERTIES
    OUTPUT_NAME fitconnect-render PREFIX "" SUFFIX ".so"
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}  # beside the program in the build tree
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(fitconnect_render_plugin PRIVATE fitconnect_render fitconnect_warnings)
  # The library's code inside the plugin stays the plugin's own (not exported, not interposed).
  target_link_options(fitconnect_render_plugin PRIVATE -Wl,--exclude-libs,ALL)
  add_dependencies(fitconnect_cli fitconnect_render_plugin)
  install(TARGETS fitconnect_render_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/fitconnect)
endif()
