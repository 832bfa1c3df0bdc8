"""Affordance fitting: vectorised RANSAC primitives and template fits from a hint."""
