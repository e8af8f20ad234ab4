# seedumi_drivers_policy: policy servers reached over the network (the openpi websocket
# protocol), implementing core/policy/policy.hpp. Its own library: only the rollout needs
# websocketpp, asio and msgpack-cxx (Debian: libwebsocketpp-dev, libasio-dev,
# libmsgpack-cxx-dev; all header-only).
# websocketpp 0.8.2 does not compile as C++20 (template-id constructors, removed in C++20),
# so its one translation unit is built as C++17 behind a C++17-clean header.
add_library(seedumi_ws_transport OBJECT ws_transport.cpp)
set_target_properties(seedumi_ws_transport PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
seedumi_layer(seedumi_ws_transport drivers)
target_compile_definitions(seedumi_ws_transport PRIVATE ASIO_STANDALONE)
target_link_libraries(seedumi_ws_transport PRIVATE Threads::Threads)

add_library(seedumi_drivers_policy STATIC msgpack_numpy.cpp openpi_policy.cpp
                                          $<TARGET_OBJECTS:seedumi_ws_transport>)
seedumi_layer(seedumi_drivers_policy drivers)
target_compile_definitions(seedumi_drivers_policy PRIVATE MSGPACK_NO_BOOST)
target_link_libraries(seedumi_drivers_policy PUBLIC seedumi_core Threads::Threads)
seedumi_warnings(seedumi_drivers_policy)
