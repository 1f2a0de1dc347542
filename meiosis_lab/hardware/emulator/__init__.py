"""meiosis_lab.hardware.emulator."""
