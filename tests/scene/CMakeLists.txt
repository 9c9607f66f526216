# tests for the scene layer
