generators: {}
