confidence: {}
