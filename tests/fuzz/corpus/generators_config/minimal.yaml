generators:
  ft:
    enabled: true
