% Makespan for a fixed horizon h: minimise the number of ticks before the last
% job ends (level 3, above objectives.lp). Ground `horizon(h)` after step(0..h).
%
% Reads:
%   run(A,J,T), start(A,S,T), tail(S,L)
% Defines:
%   late(T)            some job runs at tick T or later

#program horizon(h).

% Define
late(T) :- run(_,_,T), T < h.
late(T) :- late(T+1), T >= 0.

% Test
% a step with L ticks of work after its start must start by h - L
:- start(_,S,T), tail(S,L), T + L > h.

% Optimize
#minimize{ 1@3,T : late(T) }.
