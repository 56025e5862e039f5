% Hand-over, the schedule (R12): the arm that carries the part of put S2 may
% start hand(S2,P) at P; another arm allowed to do S2, carrying nothing and
% holding S2's tool, starts recv(S2,P) at the same tick and place. From their
% end the taking arm carries the part (carrying.lp) and does the put.
%
% Reads:
%   hand_place(S2,P), carrying(A,S2,t), allowed(A,S), arm(A,I), dur(J,D), needs(S,A,K),
%   holds(A,K,t), carry(S1,S2), hand_over, step_part(S,X), may_act(X,A,R), start(A,J,t)
% Defines:
%   passes(A,S2,t)     arm A starts handing over the part of put S2 at tick t
%   carrying(A,S2,t)   (also) the taking arm carries the part from the hand-over's end

#program step(t).

% Generate
{ start(A,hand(S2,P),t) : hand_place(S2,P) } 1 :- carrying(A,S2,t).
1 { start(B,recv(S2,P),t) : allowed(B,S2), arm(B,_), B != A } 1 :- start(A,hand(S2,P),t).

% Define
passes(A,S2,t) :- start(A,hand(S2,_),t).
carrying(B,S2,t) :- start(B,recv(S2,P),t-D), dur(recv(S2,P),D).

% Test
% the taking arm already holds the tool of the put
:- start(B,recv(S2,_),t), needs(S2,B,K), not holds(B,K,t).
% the put is done by the arm that carries the part then
:- hand_over, start(B,S2,t), carry(_,S2), not carrying(B,S2,t).

% Optimize
% level 2: a hand-over is a primitive of the giving arm (docs/reference.md, Objectives)
#minimize{ 1@2,S2,P,t : start(A,hand(S2,P),t), step_part(S2,X), may_act(X,A,R), R > 1 }.
