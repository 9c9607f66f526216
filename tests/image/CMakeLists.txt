# tests for the image layer
