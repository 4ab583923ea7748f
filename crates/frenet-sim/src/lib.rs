//! Closed-loop simulation.
