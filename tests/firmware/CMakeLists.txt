# The firmware's host side (unit) and the Cortex-M7 build run in QEMU (e2e: Release only;
# they skip themselves when the cross tools were not found at configure time).
tricert_add_test(firmware_check_unit_test SOURCES firmware_check_unit_test.cc LIBS tricert_firmware_check)
tricert_add_test(firmware_qemu_test SOURCES firmware_qemu_test.cc LIBS tricert_firmware_check LABELS e2e)
