% What the decoder reads: the plan's jobs. Everything else is recomputed.
%
% Reads: start(A,J,t)
% Defines: nothing

#show start/3.
