# V2V messages delivered 3 steps (60 ms) after they are sent instead of 1.
v2v:
  delay_steps: 3
