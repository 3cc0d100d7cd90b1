"""dem-calib: calibrate DEM contact parameters against simulated bench tests (LIGGGHTS)."""

__version__ = "0.1.0"
