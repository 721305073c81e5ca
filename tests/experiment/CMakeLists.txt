# Paper 000's experiment protocol on one scene and two objects (tandem experiment); its JSON
# document is checked through app's wire file, so the test links app too.
tandem_add_test(experiment_test LABELS integration slow
  SOURCES pick_experiment_test.cc
  LIBS tandem::experiment tandem::app nlohmann_json::nlohmann_json)
