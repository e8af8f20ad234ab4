# Episode replay: plays a recorded episode back as live streams.
target_sources(seedumi_drivers PRIVATE episode_replay_source.cpp replay_devices.cpp)
