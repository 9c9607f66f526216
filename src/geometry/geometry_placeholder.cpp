// geometry layer
