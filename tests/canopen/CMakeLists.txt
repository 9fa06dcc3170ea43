# CANopen / CiA 402 codec tests (label unit).
minorctl_add_test(canopen_codec_tests LABEL unit SOURCES
  golden_frames_test.cpp
  decoder_errors_test.cpp
  sdo_transaction_test.cpp
  units_test.cpp
  cia402_test.cpp
  classify_test.cpp)
