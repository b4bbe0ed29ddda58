# plot: PNG figures (learning curves, flights); targets land with the code.
