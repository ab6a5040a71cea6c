"""Planning an acquisition to an accuracy: the one-sigmas a plan's images will give
(`prediction`), read by name as a calibration writes them (`sigmas`)."""
