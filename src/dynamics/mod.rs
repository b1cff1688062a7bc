//! Equations of motion on elastic bearings (eqs 18–29) and their Runge–Kutta integration.
