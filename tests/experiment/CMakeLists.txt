# Paper 000's experiment protocol on one scene and two objects (tandem experiment); its JSON
# document is checked through app's wire file, so the test links app too.
tandem_add_test(experiment_test LABELS integration slow
  SOURCES pick_experiment_test.cc
  LIBS tandem::experiment tandem::app nlohmann_json::nlohmann_json)

# Issue 14 (paper 002): the FSO / FTO / RO scenes and the rows and blockers perceived in them
# at tables of 0.70-1.00 m.
tandem_add_test(doro_scenes_test LABELS integration
  SOURCES doro_scenes_test.cc
  LIBS tandem::experiment)

# Issue 14 (paper 002): the fetch from the back row by each strategy, headless, judged by
# physics; cancel and bad requests.
tandem_add_test(doro_fetch_test LABELS integration
  SOURCES doro_fetch_test.cc
  LIBS tandem::experiment)
