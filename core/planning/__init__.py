"""Planning an acquisition to an accuracy: the one-sigmas a plan's images will give
(`prediction`, at the `noises` given or measured), read by name as a calibration writes
them (`sigmas`), judged against requirements (`requirements`), the plan that meets them
(`search`) over the twin's scenarios (`scenario`), and the offset sweep's own planner
(`offset_sweep`)."""
