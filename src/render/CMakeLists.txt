# cairo renderer (issue: pictures): its own library so that the core carries no cairo dependency.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

# The options and names (layers, picture formats) without cairo: the CLI links only these and
# loads the drawing on demand (apps/fitconnect/renderer.cpp), so that a run without a picture
# does not load cairo and the 20 libraries it needs.
add_library(fitconnect_render_options options.cpp)
set_target_properties(fitconnect_render_options PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} EXPORT_NAME render_options)
target_link_libraries(fitconnect_render_options
  PUBLIC fitconnect
  PRIVATE $<BUILD_INTERFACE:fitconnect_warnings>)

add_library(fitconnect_render render.cpp)
add_library(fitconnect::render ALIAS fitconnect_render)
set_target_properties(fitconnect_render PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} EXPORT_NAME render)
target_link_libraries(fitconnect_render
  PUBLIC fitconnect fitconnect_render_options
  PRIVATE PkgConfig::CAIRO $<BUILD_INTERFACE:fitconnect_warnings>)

install(TARGETS fitconnect_render_options fitconnect_render EXPORT fitconnectTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
