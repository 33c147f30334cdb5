# Installs ris from the build tree into a scratch prefix, builds examples/downstream against it with
# find_package(ris), and runs its examples. Then builds ris again with RIS_WITH_CLOUD, RIS_WITH_SIM and
# RIS_WITH_SPEECH off, with PCL, MuJoCo, EGL, GLFW and pkg-config hidden from CMake (as on a machine without
# them), installs that, and builds and runs a downstream that asks only for ris::inference, with the same packages
# hidden: risConfig.cmake must not look for them.
# Invoked by CTest with -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=...
file(REMOVE_RECURSE "${WORK_DIR}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(hidden -DCMAKE_DISABLE_FIND_PACKAGE_PCL=ON -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON
           -DCMAKE_DISABLE_FIND_PACKAGE_OpenGL=ON -DCMAKE_DISABLE_FIND_PACKAGE_glfw3=ON
           -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON)

# The full install.
run("cmake --install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
run("configuring the downstream project" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/downstream"
    -B "${WORK_DIR}/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix")
run("building the downstream project" "${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
foreach(example 01_imagine 02_see)
  run("the downstream example ${example}" "${WORK_DIR}/build/${example}")
  message(STATUS "${run_output}")
endforeach()

# The libraries alone, without the optional components and their packages.
run("configuring ris without cloud, sim and speech" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${WORK_DIR}/lean"
    -G Ninja -DCMAKE_BUILD_TYPE=Release -DRIS_WITH_CLOUD=OFF -DRIS_WITH_SIM=OFF -DRIS_WITH_SPEECH=OFF
    -DRIS_BUILD_APP=OFF -DRIS_BUILD_TESTS=OFF -DRIS_BUILD_BENCHMARKS=OFF ${hidden})
run("building ris without cloud, sim and speech" "${CMAKE_COMMAND}" --build "${WORK_DIR}/lean")
run("installing ris without cloud, sim and speech" "${CMAKE_COMMAND}" --install "${WORK_DIR}/lean"
    --prefix "${WORK_DIR}/lean-prefix")
foreach(absent cloud sim speech dialogue robot experiments execution)
  if(EXISTS "${WORK_DIR}/lean-prefix/lib/cmake/ris/ris_${absent}Targets.cmake")
    message(FATAL_ERROR "the lean install has the component '${absent}'")
  endif()
endforeach()
run("configuring the inference-only downstream project" "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/downstream"
    -B "${WORK_DIR}/lean-build" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${WORK_DIR}/lean-prefix"
    -DRIS_DOWNSTREAM_LEAN=ON ${hidden})
run("building the inference-only downstream project" "${CMAKE_COMMAND}" --build "${WORK_DIR}/lean-build")
run("the inference-only downstream example" "${WORK_DIR}/lean-build/01_imagine")
message(STATUS "${run_output}")
# Asking that install for a component it was built without fails at configure time, naming it.
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/examples/downstream" -B "${WORK_DIR}/lean-build-full"
                        -G Ninja "-DCMAKE_PREFIX_PATH=${WORK_DIR}/lean-prefix" ${hidden}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "no component 'cloud'")
  message(FATAL_ERROR "a lean install asked for ris::cloud should fail naming it (${rc}):\n${out}\n${err}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
