# tandem_experiment: the papers' experiment protocols in simulation (issue 11, item 2): paper
# 000's select-fit-pick protocol (Fig. 6) and paper 001's grasp repeatability trials, with
# their text reports. The simulated operator and the scoring read the simulator's truth here,
# and only here; the JSON documents are app's (app/wire_experiment.cc). No HTTP, no SQLite.
add_library(tandem_experiment
  pick_experiment.cc
  pick_experiment_tables.cc
  pick_experiment_layouts.cc
  grasp_trials.cc
  oracle_world.cc
  doro_scenes.cc
  doro_fetch.cc
  doro_experiment.cc
  svg_plot.cc
)
add_library(tandem::experiment ALIAS tandem_experiment)
target_link_libraries(tandem_experiment
  PUBLIC tandem::common tandem::scene tandem::render tandem::sensor tandem::perception
         tandem::grasp tandem::sim tandem::task)
tandem_target_warnings(tandem_experiment)
