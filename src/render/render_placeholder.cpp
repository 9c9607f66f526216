// render layer
