# Voice selection (paper 002, section 5.2). Pocketsphinx, libsndfile and libsamplerate stay
# private to this module; its headers are plain values.
add_library(tandem_voice
  audio.cc
  command_grammar.cc
  open_vocabulary.cc
  recognizer.cc
)
add_library(tandem::voice ALIAS tandem_voice)
target_link_libraries(tandem_voice
  PUBLIC tandem::common
  PRIVATE tandem_pocketsphinx PkgConfig::SNDFILE)
target_compile_definitions(tandem_voice PUBLIC
  TANDEM_POCKETSPHINX_MODELDIR="${POCKETSPHINX_MODELDIR}")
tandem_target_warnings(tandem_voice)
