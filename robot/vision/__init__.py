"""OpenCV operators for the SP-POMDP (colour, shape, features), applied to one image region."""
