# RealMan arm over its JSON-over-TCP API (POSIX sockets; no vendor SDK needed).
target_sources(seedumi_drivers PRIVATE realman_protocol.cpp realman_arm.cpp)
