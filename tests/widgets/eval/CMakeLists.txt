# The Evaluation panel and the campaign form over a fake backend paced by the test.
seedumi_add_tests(widgets/eval KIND qttest LIBS seedumi_widgets_eval LABEL widgets)
