# Rig configuration files and the factory that builds their drivers.
target_sources(seedumi_drivers PRIVATE rig_config.cpp rig_factory.cpp builtin_drivers.cpp)
