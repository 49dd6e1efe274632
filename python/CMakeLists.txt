# The Python module: fitconnect._core (pybind11) plus the pure-Python package around it, assembled
# in ${PROJECT_BINARY_DIR}/python/fitconnect so that PYTHONPATH=build/python makes
# `import fitconnect` work without installing anything.
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(FITCONNECT_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
set(_package_dir ${FITCONNECT_PYTHON_DIR}/fitconnect)

# Link-time optimisation of the module through CMake (GCC: -flto=auto, the link's jobs in
# parallel) rather than pybind11's plain -flto, which runs them one by one and says so in a
# warning on every build. pybind11 adds its own flags only while this variable is undefined.
include(CheckIPOSupported)
check_ipo_supported(RESULT _ipo LANGUAGES CXX)
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ${_ipo})
pybind11_add_module(fitconnect_python MODULE src/module.cpp)
# $<1:...> keeps multi-config generators from appending a per-configuration subfolder.
set_target_properties(fitconnect_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY $<1:${_package_dir}>)
target_link_libraries(fitconnect_python PRIVATE fitconnect fitconnect_warnings)
# render() needs the cairo renderer; without it fitconnect.render raises a clear error.
if(TARGET fitconnect_render)
  target_link_libraries(fitconnect_python PRIVATE fitconnect_render)
  target_compile_definitions(fitconnect_python PRIVATE FITCONNECT_PYTHON_RENDER=1)
else()
  target_compile_definitions(fitconnect_python PRIVATE FITCONNECT_PYTHON_RENDER=0)
endif()

# The pure-Python files are copied at build time, so an edit shows up after the next build.
set(_python_files __init__.py __init__.pyi _core.pyi py.typed)
set(_copied)
foreach(file IN LISTS _python_files)
  add_custom_command(OUTPUT ${_package_dir}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/fitconnect/${file}
            ${_package_dir}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fitconnect/${file}
    COMMENT "Copying fitconnect/${file}")
  list(APPEND _copied ${_package_dir}/${file})
endforeach()
add_custom_target(fitconnect_python_files ALL DEPENDS ${_copied})
add_dependencies(fitconnect_python fitconnect_python_files)

if(FITCONNECT_BUILD_TESTS)
  # One ctest entry per pytest file. Any non-zero pytest exit fails the entry, including 5 ("no
  # tests collected"); tests/conftest.py also fails a run in which every test was skipped.
  set(_test_files test_reconstruct.py test_errors.py test_io.py test_package.py test_example.py
      test_toolkit.py test_render.py)
  set(_env PYTHONPATH=${FITCONNECT_PYTHON_DIR} PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg
      FITCONNECT_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples/python
      FITCONNECT_DATA_DIR=${FITCONNECT_DATA_DIR})
  if(TARGET fitconnect_cli)
    list(APPEND _env FITCONNECT_CLI=$<TARGET_FILE:fitconnect_cli>)
  endif()
  # In a sanitizer build (preset asan) the extension module needs the ASan runtime loaded first
  # into the (uninstrumented) interpreter; Python's own allocations are not leak-checked.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE _libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(_preload ${_libasan})
    if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                      OUTPUT_VARIABLE _libubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
      string(APPEND _preload ":${_libubsan}")
    endif()
    list(APPEND _env LD_PRELOAD=${_preload} ASAN_OPTIONS=detect_leaks=0:abort_on_error=1)
  endif()
  foreach(file IN LISTS _test_files)
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python.${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -ra -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/tests/${file}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${_env}" LABELS python)
  endforeach()
endif()
