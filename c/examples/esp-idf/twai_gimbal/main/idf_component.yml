dependencies:
  # The component in this checkout (c/). From the registry or git instead:
  #   djir: {git: "https://github.com/djir/djir.git", path: "c"}
  djir:
    path: ../../../..
