# Work around a defect of the ROS 2 Jazzy PyPI wheels, injected only by our Makefile through
# CMAKE_PROJECT_INCLUDE (a real ROS install never sees this file).
#
# The wheels' exported <pkg>::<pkg>__rosidl_generator_py targets list the wheel builder's
# /opt/python/... Python and NumPy include directories, which do not exist here, so CMake
# refuses to generate. At the end of configuration we replace every such entry of every
# imported target with this interpreter's include directories. Nothing outside the build
# tree is written.

function(_lfd_fix_imported_include_dirs)
  if(NOT LFD_PYTHON_EXECUTABLE)
    set(LFD_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}")
  endif()
  execute_process(
    COMMAND "${LFD_PYTHON_EXECUTABLE}" -c
      "import sysconfig, numpy; print(sysconfig.get_paths()['include'] + ';' + numpy.get_include())"
    OUTPUT_VARIABLE _good_dirs
    OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "pypi_wheel_include_fix: cannot ask ${LFD_PYTHON_EXECUTABLE} for its include dirs")
  endif()
  get_property(_targets DIRECTORY "${CMAKE_SOURCE_DIR}" PROPERTY IMPORTED_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(NOT _dirs)
      continue()
    endif()
    set(_fixed "")
    set(_changed FALSE)
    foreach(_dir IN LISTS _dirs)
      if(_dir MATCHES "^/opt/python/" AND NOT EXISTS "${_dir}")
        set(_changed TRUE)
      else()
        list(APPEND _fixed "${_dir}")
      endif()
    endforeach()
    if(_changed)
      list(APPEND _fixed ${_good_dirs})
      list(REMOVE_DUPLICATES _fixed)
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fixed}")
      message(STATUS "pypi_wheel_include_fix: rewrote include dirs of ${_target}")
    endif()
  endforeach()
endfunction()

cmake_language(DEFER DIRECTORY "${CMAKE_SOURCE_DIR}" CALL _lfd_fix_imported_include_dirs)
