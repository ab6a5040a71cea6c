"""The joint adjustment: one sparse least-squares problem over every detected point of
an image set, its noises estimated, and the covariance of every unknown and derived
figure (MATH.md; issue "one joint adjustment").

`parameters` holds the unknowns, `links` the rigid motions that carry a target into a
camera, `problem` the residuals and their analytic Jacobian, `solver` the fit,
`covariance` the uncertainty."""
