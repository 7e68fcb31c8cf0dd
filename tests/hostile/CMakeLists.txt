# Hostile input and kill tests, run through the installed-style binaries in bin/.
# Larger runs of the same scripts (thousands of kills or files) are run by hand, not by ctest.

# LD_PRELOAD shim that logs the committed frame count after every H5Fflush (kill_sim.py).
add_library(gran_flush_log MODULE flush_log.cpp)
target_include_directories(gran_flush_log SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(gran_flush_log PRIVATE ${HDF5_C_LIBRARIES} ${CMAKE_DL_LIBS} gran::warnings)

add_test(NAME hostile.kill_sim
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_sim.py
    --bin ${PROJECT_BINARY_DIR}/bin --shim $<TARGET_FILE:gran_flush_log>
    --out ${CMAKE_CURRENT_BINARY_DIR}/kill_sim --kills 10 --resume-every 2
    --min-delay 0.1 --max-delay 0.5 --collision-log all --frames 400)
set_tests_properties(hostile.kill_sim PROPERTIES TIMEOUT 300)
# The same for kills of `gran-sim --resume`: the resumed file keeps its frames and every new one.
add_test(NAME hostile.kill_resume
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_sim.py
    --bin ${PROJECT_BINARY_DIR}/bin --shim $<TARGET_FILE:gran_flush_log>
    --out ${CMAKE_CURRENT_BINARY_DIR}/kill_resume --kills 10 --resume-every 2 --kill-resumes
    --min-delay 0.1 --max-delay 0.5 --collision-log all --frames 400)
set_tests_properties(hostile.kill_resume PROPERTIES TIMEOUT 300)

# Every write of the frames at which the per-frame chunk indices' roots first split (chunk 65,
# HDF5's default istore_k of 32) and at which the first leaf splits after that (chunk 128): a
# kill after any one of them loses no completed frame.
add_test(NAME hostile.split_kill
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/split_kill.py
    --bin ${PROJECT_BINARY_DIR}/bin --shim $<TARGET_FILE:gran_flush_log>
    --out ${CMAKE_CURRENT_BINARY_DIR}/split_kill --frame 64 --frame 127 --particles 16
    --resume-every 16)
set_tests_properties(hostile.split_kill PROPERTIES TIMEOUT 900)

# Every write of the first frame whose collision rows are flushed mid-frame (every collision
# logged, the rows cross a collision chunk): gran, h5py, h5dump, MDAnalysis and validate agree
# on every killed file.
add_test(NAME hostile.split_kill_log
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/split_kill.py
    --bin ${PROJECT_BINARY_DIR}/bin --shim $<TARGET_FILE:gran_flush_log>
    --out ${CMAKE_CURRENT_BINARY_DIR}/split_kill_log --crossing-frame
    --collision-log all --particles 256 --resume-every 16)
set_tests_properties(hostile.split_kill_log PROPERTIES TIMEOUT 900)

add_test(NAME hostile.corpus
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_corpus.py
    --bin ${PROJECT_BINARY_DIR}/bin --python ${PROJECT_BINARY_DIR}/python
    --out ${CMAKE_CURRENT_BINARY_DIR}/corpus --random 24)
set_tests_properties(hostile.corpus PROPERTIES TIMEOUT 300)

# A full disk at four sizes of a tmpfs the script mounts itself (skipped, 77, without root or
# mount permission): writes refused from the file's creation to a late frame.
add_test(NAME hostile.disk_full
  COMMAND ${GRAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/disk_full.py
    --bin ${PROJECT_BINARY_DIR}/bin --shim $<TARGET_FILE:gran_flush_log>
    --out ${CMAKE_CURRENT_BINARY_DIR}/disk_full --size 40k --size 96k --size 400k --size 1m)
set_tests_properties(hostile.disk_full PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
