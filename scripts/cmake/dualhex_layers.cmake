# The layers' boundary (top-level CMakeLists.txt: physics <- controller <- plugin <- apps),
# checked at configure time once every target is defined: neither dualhex_physics nor
# dualhex_controller may link MuJoCo, directly or through anything they link, and
# dualhex_physics may not link the controller (or anything else of dualhex but itself).
# The headers are checked by the tests (tests/CMakeLists.txt: the physics and controller tests
# link only their library, so a MuJoCo include would not compile; layer_boundary_check).

# All that TARGET links, transitively: its LINK_LIBRARIES and INTERFACE_LINK_LIBRARIES and
# theirs, generator expressions kept as written (a $<BUILD_INTERFACE:mujoco::mujoco> counts).
function(_dualhex_link_closure target out_var)
  set(seen "")
  set(todo "${target}")
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${t}")
    if(NOT TARGET "${t}")
      continue()
    endif()
    get_target_property(imported "${t}" IMPORTED)
    set(libs "")
    if(NOT imported)
      get_target_property(direct "${t}" LINK_LIBRARIES)
      if(direct)
        list(APPEND libs ${direct})
      endif()
    endif()
    get_target_property(iface "${t}" INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND libs ${iface})
    endif()
    foreach(lib IN LISTS libs)
      # $<BUILD_INTERFACE:x>, $<LINK_ONLY:x>, ...: check the name inside as well.
      string(REGEX REPLACE "^\\$<[A-Z_]+:(.*)>$" "\\1" inner "${lib}")
      list(APPEND todo "${lib}" "${inner}")
    endforeach()
  endwhile()
  list(REMOVE_ITEM seen "${target}")
  set(${out_var} "${seen}" PARENT_SCOPE)
endfunction()

foreach(_dualhex_layer dualhex_physics dualhex_controller)
  _dualhex_link_closure(${_dualhex_layer} _dualhex_links)
  foreach(_dualhex_lib IN LISTS _dualhex_links)
    string(TOLOWER "${_dualhex_lib}" _dualhex_lib_lc)
    if(_dualhex_lib_lc MATCHES "mujoco")
      message(FATAL_ERROR "${_dualhex_layer} links '${_dualhex_lib}': physics/ and controller/ must not "
                          "depend on MuJoCo (only plugin/ and apps/ may; scripts/cmake/dualhex_layers.cmake)")
    endif()
    if(_dualhex_layer STREQUAL "dualhex_physics" AND _dualhex_lib_lc MATCHES "dualhex")
      message(FATAL_ERROR "dualhex_physics links '${_dualhex_lib}': physics/ depends on Eigen only, never "
                          "on the controller or the plugin (scripts/cmake/dualhex_layers.cmake)")
    endif()
  endforeach()
endforeach()
