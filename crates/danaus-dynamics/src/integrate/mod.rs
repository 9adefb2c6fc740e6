//! Lie-group Runge-Kutta integrators (under construction).
