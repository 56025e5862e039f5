% Storage capacity: a part occupies its storage place from the start of its
% stow until the end of its unstow; a part stored there at the start (every
% spare at its location) from tick 0 until the end of its unstow. At no tick
% do more parts occupy a place than its capacity (R13).
%
% Reads:
%   capacity(P,N), seq(X,N,L,C), table(X,C,V,W), init_stored(X,P), begun(S,t), done(S,t)
% Defines:
%   stow_in(X,N,P)     the N-th action of part X stows it at place P, which has a capacity
%   next_unstow(X,N,M) the unstow that takes X out again after its stow N is its M-th action
%   kept(X,P)          part X is stored at place P, which has a capacity, at the start
%   first_unstow(X,M)  the first unstow still to do on part X is its M-th action
%   taken_again(X,N,t) / taken_first(X,t)   that unstow has ended by tick t
%   in_store(X,P,t)    part X occupies storage place P during tick t

% Define
stow_in(X,N,P) :- seq(X,N,_,stow), table(X,stow,_,P), capacity(P,_).
next_unstow(X,N,M) :- stow_in(X,N,_), M = #min{ M2 : seq(X,M2,_,unstow), M2 > N }, M != #sup.
kept(X,P) :- init_stored(X,P), capacity(P,_).
first_unstow(X,M) :- kept(X,_), M = #min{ M2 : seq(X,M2,_,unstow) }, M != #sup.

#program step(t).

% Define
taken_again(X,N,t) :- next_unstow(X,N,M), done(act(X,M),t).
in_store(X,P,t) :- stow_in(X,N,P), begun(act(X,N),t), not taken_again(X,N,t).
taken_first(X,t) :- first_unstow(X,M), done(act(X,M),t).
in_store(X,P,t) :- kept(X,P), not taken_first(X,t).

% Test
:- capacity(P,C), #count{ X : in_store(X,P,t) } > C.
