# The episode browser against a real catalog in a temporary folder; in the studio's main
# window; and the studio's real paired-replay launcher on the sim robot.
seedumi_add_tests(widgets/browser KIND qttest NAMES tst_episode_browser tst_episode_replay
                  LIBS seedumi_studio_controllers
                  SOURCES browser_test_catalog.hpp fake_replay_launcher.hpp LABEL widgets)
seedumi_add_tests(widgets/browser KIND qttest NAMES tst_browser_studio tst_studio_replay_launcher
                  LIBS seedumi_studio_app SOURCES browser_test_catalog.hpp LABEL widgets)
