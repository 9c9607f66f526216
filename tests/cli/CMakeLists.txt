# tests for the cli layer
