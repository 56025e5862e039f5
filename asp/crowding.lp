% Crowding: two arms never work at one place in the same tick (R4), and never
% on one part at the same time (R6: a part's actions happen one by one).
%
% Reads:
%   run(A,J,t), place_of(J,P), step_part(S,X), companion(J)
% Defines:
%   occupies(A,P,t)    arm A works at place P during tick t
%   working(A,X,t)     arm A works on part X during tick t

#program step(t).

% Define
% a hand-over's taking arm works with the giving arm, which occupies the place (R12)
occupies(A,P,t) :- run(A,J,t), place_of(J,P), not companion(J).
working(A,X,t)  :- run(A,S,t), step_part(S,X).

% Test
:- occupies(A,P,t), occupies(B,P,t), A < B.
:- working(A,X,t), working(B,X,t), A < B.
