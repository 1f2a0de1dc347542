"""meiosis_lab.hardware.driver."""
