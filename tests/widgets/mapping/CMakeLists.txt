# The calibration wizard paced by a fake backend (no pipeline, no libtorch run); end to end at
# tiny scale on the sim rig through the studio's real backend; the Mapping panel over the
# catalog registry in a temporary data root.
seedumi_add_tests(widgets/mapping KIND qttest NAMES tst_wizard_fake_backend
                  LIBS seedumi_widgets_mapping SOURCES fake_calibration_backend.hpp
                  LABEL widgets)
seedumi_add_tests(widgets/mapping KIND qttest
                  NAMES tst_mapping_panel tst_wizard_accept tst_wizard_cancel_reject
                        tst_catalog_mapping_registry
                  LIBS seedumi_studio_app SOURCES wizard_test_util.hpp LABEL widgets)
