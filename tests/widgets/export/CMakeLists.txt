# The Export dialog over a fake backend paced by the test.
seedumi_add_tests(widgets/export KIND qttest LIBS seedumi_widgets_export LABEL widgets)
