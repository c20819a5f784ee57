# Fails, naming the files, when clang-format (with the repository's .clang-format) would change
# any C++ source of controllers/, plugins/, tools/, python/ or tests/.
#   cmake -DCLANG_FORMAT=clang-format -DSOURCE=<repository> -P format_test.cmake
file(GLOB_RECURSE sources ${SOURCE}/controllers/*.cc ${SOURCE}/controllers/*.h ${SOURCE}/plugins/*.cc
     ${SOURCE}/plugins/*.h ${SOURCE}/tools/*.cc ${SOURCE}/tools/*.h ${SOURCE}/python/*.cc
     ${SOURCE}/python/*.h ${SOURCE}/tests/*.cc
     ${SOURCE}/tests/*.h)
execute_process(COMMAND ${CLANG_FORMAT} --style=file --dry-run --Werror ${sources}
                RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE diagnostics)
list(LENGTH sources count)
if(NOT status EQUAL 0)
  string(REGEX MATCHALL "[^\n]*: (warning|error):" places "${diagnostics}")
  list(REMOVE_DUPLICATES places)
  list(JOIN places "\n" names)
  message(FATAL_ERROR "clang-format (of ${count} files) would change:\n${names}\n"
                      "(run clang-format -i on them)")
endif()
message(STATUS "clang-format: ${count} files formatted")
