# tests for the render layer
