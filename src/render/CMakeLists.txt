# cairo renderer (issue: pictures): its own library so that the core carries no cairo dependency.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

add_library(fitconnect_render render.cpp)
add_library(fitconnect::render ALIAS fitconnect_render)
set_target_properties(fitconnect_render PROPERTIES POSITION_INDEPENDENT_CODE ON
                      VERSION ${PROJECT_VERSION} EXPORT_NAME render)
target_link_libraries(fitconnect_render
  PUBLIC fitconnect
  PRIVATE PkgConfig::CAIRO $<BUILD_INTERFACE:fitconnect_warnings>)

install(TARGETS fitconnect_render EXPORT fitconnectTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
