# End-to-end tests that drive the real executables on the simulated rigs. Serial: the crash
# test measures loss against wall-clock instants, and a parallel test competing for the two
# cores would measure the machine instead.
seedumi_add_tests(app KIND gtest LIBS seedumi_core nlohmann_json::nlohmann_json
                  DEFINITIONS SEEDUMI_CLI="$<TARGET_FILE:seedumi>" DEPENDS seedumi
                  TIMEOUT 900 SERIAL)
