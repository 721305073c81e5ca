tandem_add_test(sensor_test LABELS unit
  SOURCES
    depth_model_test.cc
    false_color_test.cc
    recorded_source_test.cc
    snapshot_io_test.cc
  # tandem_pcl: the PCD test reads EncodeCloudPcd's bytes back through PCL itself.
  LIBS tandem::sensor tandem_pcl)
