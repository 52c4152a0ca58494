# Degraded sensing and communication together: radar noise x3, 20 % V2V loss, 3-step V2V delay.
radar:
  range_noise_std: 0.6
  range_rate_noise_std: 0.3
v2v:
  loss: 0.2
  delay_steps: 3
