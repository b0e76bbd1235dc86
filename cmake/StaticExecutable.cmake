# Sets SCARASIM_STATIC_EXECUTABLE (ON/OFF) and SCARASIM_STATIC_EXECUTABLE_OPTIONS: the link options of a
# fully static executable whose exceptions are found through .eh_frame_hdr (crtbegin.o, not crtbeginT.o:
# cmake/static-eh.specs), when the compiler is GCC and glibc's static archives are installed (Debian's
# libc6-dev has them). The check builds and runs a static program that throws through a function, catches
# it, writes to std::cout and joins a std::thread; any failure keeps the dynamic executable.
set(SCARASIM_STATIC_EXECUTABLE OFF)
set(SCARASIM_STATIC_EXECUTABLE_OPTIONS "")
# With lld (Debian's lld package) the executable is also linked with the functions a typical process
# executes first, side by side (cmake/scarasim.symbol-order, made by scripts/order_symbols.sh): a run then
# touches 20 fewer 64 KB windows of code, each a page fault here (SCARASIM_LINK_ORDER, default ON).
option(SCARASIM_LINK_ORDER "Link the static executable with lld in the order of cmake/scarasim.symbol-order" ON)
set(SCARASIM_STATIC_EXECUTABLE_LLD OFF)

# scarasim_check_static(RESULT OPTIONS...): builds and runs the check program with these link options.
function(scarasim_check_static result)
  set(dir ${CMAKE_BINARY_DIR}/CMakeFiles/static-executable-check)
  file(WRITE ${dir}/check.cpp [=[
#include <iostream>
#include <stdexcept>
#include <thread>
[[gnu::noinline]] void fail(int x) { if (x > 0) throw std::runtime_error("thrown"); }
int main(int argc, char**) {
    int caught = 0;
    try { fail(argc); } catch (const std::exception& e) { caught = std::string(e.what()) == "thrown"; }
    int ran = 0;
    std::thread t([&] { ran = 1; });
    t.join();
    std::cout << "static executable: exceptions " << caught << ", thread " << ran << std::endl;
    return caught && ran ? 0 : 1;
}
]=])
  try_run(run_result compile_result
          SOURCES ${dir}/check.cpp
          CMAKE_FLAGS -DCMAKE_CXX_STANDARD=17
          LINK_OPTIONS ${ARGN}
          COMPILE_OUTPUT_VARIABLE compile_output
          RUN_OUTPUT_VARIABLE run_output)
  if(compile_result AND run_result EQUAL 0)
    set(${result} ON PARENT_SCOPE)
  else()
    set(${result} OFF PARENT_SCOPE)
  endif()
endfunction()

if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  set(options -static "-specs=${CMAKE_CURRENT_LIST_DIR}/static-eh.specs" -Wl,--eh-frame-hdr)
  set(order_file ${CMAKE_CURRENT_LIST_DIR}/scarasim.symbol-order)
  set(lld_options -fuse-ld=lld "-Wl,--symbol-ordering-file=${order_file}" -Wl,--no-warn-symbol-ordering)
  if(NOT DEFINED SCARASIM_STATIC_EXECUTABLE_WORKS)
    scarasim_check_static(works ${options})
    set(SCARASIM_STATIC_EXECUTABLE_WORKS ${works} CACHE INTERNAL "A static executable links and catches exceptions")
  endif()
  if(SCARASIM_STATIC_EXECUTABLE_WORKS AND SCARASIM_LINK_ORDER AND NOT DEFINED SCARASIM_STATIC_EXECUTABLE_LLD_WORKS)
    scarasim_check_static(works ${options} ${lld_options})
    set(SCARASIM_STATIC_EXECUTABLE_LLD_WORKS ${works} CACHE INTERNAL "lld links the static executable in a given order")
  endif()
  if(SCARASIM_STATIC_EXECUTABLE_WORKS)
    set(SCARASIM_STATIC_EXECUTABLE ON)
    set(SCARASIM_STATIC_EXECUTABLE_OPTIONS ${options})
    if(SCARASIM_LINK_ORDER AND SCARASIM_STATIC_EXECUTABLE_LLD_WORKS)
      set(SCARASIM_STATIC_EXECUTABLE_LLD ON)
      list(APPEND SCARASIM_STATIC_EXECUTABLE_OPTIONS ${lld_options})
    endif()
  endif()
endif()
if(SCARASIM_STATIC_EXECUTABLE_LLD)
  message(STATUS "scarasim executable: static (glibc, libstdc++ and libgcc linked in), lld in the order of cmake/scarasim.symbol-order")
elseif(SCARASIM_STATIC_EXECUTABLE)
  message(STATUS "scarasim executable: static (glibc, libstdc++ and libgcc linked in); no lld: functions in the default order (apt-get install lld)")
else()
  message(STATUS "scarasim executable: dynamic, non-PIE (a static executable did not build or run here)")
endif()
