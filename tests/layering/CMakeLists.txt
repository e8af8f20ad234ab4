# Source-tree checks, no build needed: the include layering of
# docs/ARCHITECTURE.md and the .clang-format style. Run: ctest -L layering
find_program(SEEDUMI_PYTHON3 NAMES python3)
if(NOT SEEDUMI_PYTHON3)
  message(FATAL_ERROR "tests/layering needs python3 (standard library only) for check_includes.py")
endif()
# Pinned to clang-format 14 (Debian's /usr/bin/clang-format): other versions
# format some constructs differently and would report drift that is not there.
find_program(SEEDUMI_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(NOT SEEDUMI_CLANG_FORMAT)
  message(FATAL_ERROR "tests/layering needs clang-format 14 for check_format.sh "
                      "(apt-get install clang-format, or set SEEDUMI_CLANG_FORMAT)")
endif()

set(layering_dir ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME layering_includes
  COMMAND ${SEEDUMI_PYTHON3} ${layering_dir}/check_includes.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME layering_includes_selftest
  COMMAND ${SEEDUMI_PYTHON3} ${layering_dir}/check_includes.py --self-test)
add_test(NAME format_check
  COMMAND bash ${layering_dir}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering_includes layering_includes_selftest format_check
  PROPERTIES LABELS layering TIMEOUT 120)
set_tests_properties(format_check PROPERTIES ENVIRONMENT "CLANG_FORMAT=${SEEDUMI_CLANG_FORMAT}")
