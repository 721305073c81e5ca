# Issue 14, item 7: voice selection (paper 002, section 5.2). The recognizer's tests speak with
# Debian's espeak-ng (installed by tandem.sh) and decode with the real pocketsphinx model.
tandem_add_test(voice_test LABELS unit
  SOURCES audio_test.cc command_grammar_test.cc recognizer_test.cc
  LIBS tandem::voice)
