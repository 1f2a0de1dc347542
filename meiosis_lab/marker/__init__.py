"""meiosis_lab.marker."""
