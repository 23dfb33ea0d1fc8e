# cmake -DBUILD_DIR=... -P install_test.cmake: installs the build into a temporary prefix and flies the
# installed trainer from a temporary folder with PAVTRAINER_DATA unset, naming the scenario and the pilot
# script by their built-in names. The session must say it read the installed scenario: the compiled-in source
# tree is the binary's last fallback, so the file alone would not show the installed data was found.
if(DEFINED ENV{TMPDIR} AND IS_DIRECTORY "$ENV{TMPDIR}")
  set(tmp "$ENV{TMPDIR}")
else()
  set(tmp "/tmp")
endif()
string(RANDOM LENGTH 10 tag)
set(root "${tmp}/pavtrainer-install-test-${tag}")
set(prefix "${root}/prefix")
set(work "${root}/work")
file(MAKE_DIRECTORY "${work}")

function(fail)
  string(JOIN "" text ${ARGN})
  message(FATAL_ERROR "${text}\n(left in ${root})")
endfunction()

execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  fail("cmake --install failed (${rc}): ${out}${err}")
endif()
foreach(f bin/pavtrainer share/pavtrainer/scenarios/paper-headon.json share/pavtrainer/pilots/headon-timeline.json
          share/pavtrainer/input/gamecontrollerdb.txt share/pavtrainer/schema/session-v1.schema.json)
  if(NOT EXISTS "${prefix}/${f}")
    fail("not installed: ${prefix}/${f}")
  endif()
endforeach()

set(exe "${prefix}/bin/pavtrainer")
function(run expect_rc)
  execute_process(COMMAND "${CMAKE_COMMAND}" -E env --unset=PAVTRAINER_DATA "${exe}" ${ARGN}
                  WORKING_DIRECTORY "${work}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expect_rc)
    fail("pavtrainer ${ARGN}: exit ${rc}, expected ${expect_rc}\n${out}${err}")
  endif()
  set(run_err "${err}" PARENT_SCOPE)
endfunction()

run(0 fly --scenario paper-headon --duration 2 --record out.json)
if(NOT EXISTS "${work}/out.json")
  fail("no ${work}/out.json")
endif()
file(READ "${work}/out.json" session)
string(JSON status GET "${session}" summary status)
string(JSON path GET "${session}" header scenario_path)
string(JSON control_hz GET "${session}" header rates control_hz)
string(JSON frames LENGTH "${session}" frames)
math(EXPR expect_frames "2 * ${control_hz} + 1")
if(NOT status STREQUAL "completed" OR NOT frames EQUAL expect_frames)
  fail("out.json: status ${status}, ${frames} frames; expected completed, ${expect_frames}")
endif()
if(NOT path STREQUAL "${prefix}/share/pavtrainer/scenarios/paper-headon.json")
  fail("out.json: scenario_path = ${path}: not the installed scenario")
endif()

run(0 fly --scenario paper-headon --duration 0.5 --pilot script:headon-timeline)
run(2 fly --scenario no-such-scenario)
if(NOT run_err MATCHES "no-such-scenario" OR NOT run_err MATCHES "paper-headon")
  fail("an unknown scenario name: the message must name it and list the built-in ones: ${run_err}")
endif()

file(REMOVE_RECURSE "${root}")
