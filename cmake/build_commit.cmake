# Run at every build (cmake -P): writes OUT, the commit the sources are at, with "-dirty"
# when tracked files have uncommitted changes. OUT is rewritten only when that changes, so
# an unchanged tree recompiles nothing. Configure time alone is not enough: a build
# directory configured once would stamp every later commit with the first one.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no
                  WORKING_DIRECTORY ${SRC}
                  OUTPUT_VARIABLE changes ERROR_QUIET)
  if(changes)
    set(commit "${commit}-dirty")
  endif()
endif()
set(text "#pragma once\n// Generated at every build by cmake/build_commit.cmake.\nnamespace shearcell::build {\ninline constexpr const char* commit = \"${commit}\";\n}  // namespace shearcell::build\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
