# A tray order for `scoopcell ctl start` (the service knows what its sources hold).
order:
  - {item: meatball, count: 1, target: plate}
  - {item: meatball, count: 1, target: bowl}
