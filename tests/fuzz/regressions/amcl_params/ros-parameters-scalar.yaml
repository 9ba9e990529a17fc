amcl:
  ros__parameters: 5
