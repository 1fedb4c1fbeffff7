//! Plots of traces (PNG and SVG) with a bundled font.
