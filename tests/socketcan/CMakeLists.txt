# SocketCAN transport. The unit tests drive the send path and the decoders with fakes and run
# anywhere; the hil tests need a real vcan (run them through tools/scripts/with-vcan, as
# tools/scripts/hil-tests does) and report SKIPPED with the reason where there is none.
if(TARGET minorctl::socketcan)
  minorctl_add_test(socketcan_unit_tests LABEL unit
    SOURCES socketcan_unit_test.cpp LIBS minorctl::socketcan)
  minorctl_add_test(socketcan_hil_tests LABEL hil
    SOURCES socketcan_hil_test.cpp LIBS minorctl::socketcan)
endif()
