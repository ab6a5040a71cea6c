"""Camera backends (core.acquisition.capture.Camera)."""
