# `magdot view`: the HTTP and WebSocket server (Boost.Beast), the messages
# of the page (nlohmann-json), and the page itself (web/), with three.js
# from npm (web/package-lock.json, installed by scripts/bootstrap.sh) copied
# into the build tree: the page needs no network.
include(GNUInstallDirs)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
add_library(magdot_view STATIC http_server.cpp view_model.cpp)
target_link_libraries(magdot_view PUBLIC magdot_dds magdot_common PRIVATE Boost::boost nlohmann_json::nlohmann_json
                      Threads::Threads)
target_include_directories(magdot_view PUBLIC ${PROJECT_SOURCE_DIR}/tools)

set(web_out ${CMAKE_BINARY_DIR}/share/magdot/web)
set(three ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/three)
if(NOT EXISTS ${three}/build/three.module.js)
  message(FATAL_ERROR "tools/view/web/node_modules has no three.js: run `bash scripts/bootstrap.sh deps` "
                      "(npm ci in tools/view/web)")
endif()
set(web_files)
foreach(f index.html view.js view.css)
  add_custom_command(OUTPUT ${web_out}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/web/${f} ${web_out}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/${f} VERBATIM)
  list(APPEND web_files ${web_out}/${f})
endforeach()
foreach(f build/three.module.js build/three.core.js examples/jsm/controls/OrbitControls.js)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${web_out}/lib/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${three}/${f} ${web_out}/lib/${name}
    DEPENDS ${three}/${f} VERBATIM)
  list(APPEND web_files ${web_out}/lib/${name})
endforeach()
add_custom_target(magdot_web ALL DEPENDS ${web_files})
add_dependencies(magdot_view magdot_web)
install(DIRECTORY ${web_out} DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot COMPONENT runtime)
