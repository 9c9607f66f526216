// image layer
